operator:
  scale: nan
