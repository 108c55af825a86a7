seiko:
  contact:
    f_min: 5
  contact:
    f_max: 1
