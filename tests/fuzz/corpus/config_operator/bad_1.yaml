operator: {}
remote_devices: {max_age: 0}
