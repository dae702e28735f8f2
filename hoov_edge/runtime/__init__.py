"""The live runtime: onnxruntime engine, tracker state machine, pipeline, demo and benchmarks (no torch)."""
