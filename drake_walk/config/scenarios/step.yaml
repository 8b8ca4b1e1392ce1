# A platform 5 cm high and 0.8 m long: step up onto it and down off it.
walk:
  steps: 10
ground:
  steps:
    - start: 0.8
      length: 0.8
      height: 0.05
