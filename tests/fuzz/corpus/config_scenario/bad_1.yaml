object: {size: [0.1, 0.1], mass: 1}
