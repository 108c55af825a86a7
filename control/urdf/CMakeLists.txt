# bimanual_control_urdf: init-time loader that turns a URDF (urdfdom) into the fixed-size model. The one
# part of control that reads a file; nothing in the loop core links it. TinyXML (urdfdom's own XML
# parser) reads the joint graph first, to refuse a closed loop before urdfdom builds it.
bimanual_module(bimanual_control_urdf SOURCES src/urdf_loader.cpp PUBLIC bimanual_control_model
  PRIVATE urdfdom::urdfdom_model PkgConfig::TINYXML)
