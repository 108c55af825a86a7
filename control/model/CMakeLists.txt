# bimanual_control_model: the constant model of a serial arm and its algorithms on a Data workspace
# (header-only templates on the joint count).
bimanual_module(bimanual_control_model PUBLIC bimanual_control_math bimanual_hal)
# Debug builds arm Eigen's own guard: any heap allocation inside a region marked with
# Eigen::internal::set_is_malloc_allowed(false) asserts.
target_compile_definitions(bimanual_control_model INTERFACE $<$<CONFIG:Debug>:EIGEN_RUNTIME_NO_MALLOC>)
