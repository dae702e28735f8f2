description: MAX98357A I2S class-D amplifier; SD_MODE driven by a GPIO (high = on, left channel).
compatible: "hoov,max98357a"
properties:
  sd-mode-gpios:
    type: phandle-array
    required: true
    description: SD_MODE pin.
