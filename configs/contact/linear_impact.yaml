# Linear spring-dashpot, soil sphere on a steel plane:
#   seedbed contact configs/contact/linear_impact.yaml --impact 1.0 --angle 30
materials:
  soil:  {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
  steel: {density: 7850, youngs_modulus: 2.0e11, poisson_ratio: 0.3}
contact:
  pairs:
    - materials: [soil, steel]
      model: linear
      restitution: 0.45
      friction: 0.33
      rolling_friction: 0.15
      params:
        normal_stiffness: 1.0e4        # k_n [N/m]
        tangential_stiffness: 2857     # k_t [N/m], default (2/7) k_n
bodies:
  a: {shape: sphere, radius: 0.005, material: soil}
  b: {shape: plane, material: steel}
motion: sliding.csv
