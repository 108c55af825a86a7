# TÿÿÿÿÿÿÿThis file: the admittance ]and.
name: stack_push_admittance
duration_s: 10.0
seed: 1
system: .               # ote_operator: staal}
