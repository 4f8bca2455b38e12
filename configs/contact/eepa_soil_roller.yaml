# A 10 mm soil sphere against the steel roller surface (a plane at this scale), the paper's
# roller-soil pair: restitution 0.45, friction and rolling friction as particle-particle (SPEC 2).
#   seedbed contact configs/contact/eepa_soil_roller.yaml --impact 1.0
materials:
  soil:  {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
  steel: {density: 7850, youngs_modulus: 2.0e11, poisson_ratio: 0.3}
contact:
  pairs:
    - materials: [soil, steel]
      model: eepa
      restitution: 0.45
      friction: 0.33
      rolling_friction: 0.15
bodies:
  a: {shape: sphere, radius: 0.005, material: soil}
  b: {shape: plane, material: steel}
motion: eepa_cycle.csv
