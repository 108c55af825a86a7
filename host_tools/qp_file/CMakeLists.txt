# bimanual_host_qp_file: the plain-text QP file format (docs/qp_file_format.md): reader, writer and
# SEIKO's QP recorder, for bench_qp, the QP tests and offline diagnosis. Never in a real-time cycle.
bimanual_module(bimanual_host_qp_file SOURCES src/qp_file.cpp PUBLIC bimanual_control_qp bimanual_control_seiko)
