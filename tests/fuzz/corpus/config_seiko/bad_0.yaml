seiko:
  weights: {posture: abc}
