robot:
  urdf: ../robots/panda/panda.urdf
robot:
  base_link: x
