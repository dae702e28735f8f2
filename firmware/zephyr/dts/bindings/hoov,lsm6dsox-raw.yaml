description: |
  LSM6DSOX 6-axis IMU driven by the hoov-edge portable driver (FIFO streaming), not by Zephyr's
  sensor driver (which has no FIFO support).
compatible: "hoov,lsm6dsox-raw"
include: spi-device.yaml
properties:
  int1-gpios:
    type: phandle-array
    required: true
    description: INT1 (FIFO watermark / overrun), active high.
