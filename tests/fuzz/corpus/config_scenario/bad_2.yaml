commands:
  - {t: 1, mode: dance}
