from hoov_edge.runtime.hugepages import entry

# the same entry as the console script (a streaming command restarts once with huge pages; the restarted
# process, which is `python -m hoov_edge ...` with the tunable set, does not restart again)
entry()
