loop: {period_s: -1}
