fic:
  xi: 2
