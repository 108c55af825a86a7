fic:
  unknown_key: 1
