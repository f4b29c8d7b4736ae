name: x
seed: 1
duration_s: 10
sweep:
  - {keys: spacecraft.inertia_kgm2, values: &a0 [200, 201, 202, 203, 204, 205, 206, 207, 208, 209]}
  - {keys: seed, values: &a1 [*a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0, *a0]}
  - {keys: seed, values: &a2 [*a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1, *a1]}
  - {keys: seed, values: &a3 [*a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2, *a2]}
  - {keys: seed, values: &a4 [*a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3, *a3]}
  - {keys: seed, values: &a5 [*a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4, *a4]}
  - {keys: seed, values: &a6 [*a5, *a5, *a5, *a5, *a5, *a5, *a5, *a5, *a5, *a5]}
  - {keys: seed, values: &a7 [*a6, *a6, *a6, *a6, *a6, *a6, *a6, *a6, *a6, *a6]}
  - {keys: seed, values: &a8 [*a7, *a7, *a7, *a7, *a7, *a7, *a7, *a7, *a7, *a7]}
