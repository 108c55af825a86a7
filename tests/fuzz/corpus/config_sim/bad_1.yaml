sim:
  haptic: {command_delay: 10}
