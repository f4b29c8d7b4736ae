name: x
seed: 1
duration_s: 10
spacecraft: &s {inertia_kgm2: *s}
