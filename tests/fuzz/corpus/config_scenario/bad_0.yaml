name: x
duration: -1
