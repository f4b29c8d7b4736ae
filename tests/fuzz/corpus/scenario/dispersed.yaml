name: s
seed: 1
duration_s: 10
spacecraft: {inertia_kgm2: !normal {mean: 200, std: 10}}
controller: {kd_nms_per_rad: !choice {values: [200, 226], weights: [1, 2]}}
#set controller.kp_nm_per_rad=12
