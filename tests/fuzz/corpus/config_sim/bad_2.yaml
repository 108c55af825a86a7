sim: {urdf: 3}
