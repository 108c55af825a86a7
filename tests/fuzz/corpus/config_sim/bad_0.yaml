sim:
  dt: 0
