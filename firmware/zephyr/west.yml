# West manifest: pins upstream Zephyr v4.2.0 (the tree the APIs in src/ were checked against) and
# only the modules an nRF52840 build needs.
#   west init -l firmware/zephyr && west update
manifest:
  self:
    path: hoov-firmware
  remotes:
    - name: zephyrproject-rtos
      url-base: https://github.com/zephyrproject-rtos
  projects:
    - name: zephyr
      remote: zephyrproject-rtos
      revision: v4.2.0
      import:
        name-allowlist:
          - cmsis_6
          - hal_nordic
