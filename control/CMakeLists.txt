# control: the algorithms of the paper's Fig. 2, real-time code on plain values (Eigen and the
# HAL's value types; no device, no DDS, no file). One folder per part, each its own target.
add_subdirectory(math)        # SE(3)/SO(3), spatial algebra: bimanual_control_math
add_subdirectory(model)       # fixed-size rigid-body model (Pinocchio-style): bimanual_control_model
add_subdirectory(qp)          # fixed-size dense QP solver: bimanual_control_qp
add_subdirectory(seiko)       # Task-Space SEIKO: bimanual_control_seiko
add_subdirectory(fic)         # interaction controller laws: bimanual_control_fic
add_subdirectory(admittance)  # admittance and external-wrench estimator: bimanual_control_admittance
add_subdirectory(operator)    # Sigma.7 mapping and force feedback: bimanual_control_operator
add_subdirectory(pipeline)    # one cycle of the controller, Fig. 2: bimanual_control_pipeline
if(NOT BIMANUAL_CORE_ONLY)
  add_subdirectory(urdf)      # init-time: URDF -> model (urdfdom): bimanual_control_urdf
endif()
