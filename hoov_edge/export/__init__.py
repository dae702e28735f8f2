"""ONNX export, quantisation, parity and accuracy validation of HOOV checkpoints (imports torch/onnx).

``hoov-edge export --checkpoint CKPT --target PROFILE --out DIR`` (see docs/export.md); the library entry
point is :func:`hoov_edge.export.report.run_export`.
"""
