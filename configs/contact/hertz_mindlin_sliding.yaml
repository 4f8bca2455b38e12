# Hertz-Mindlin between two soil spheres, sheared at constant overlap (sliding.csv): the tangential
# force follows the Mindlin spring until the Coulomb limit 0.33 f_n, then slides.
#   seedbed contact configs/contact/hertz_mindlin_sliding.yaml --plot hm.png
# A head-on impact rebounds with e = 0.55 (the EDEM damping is exact for Hertz contacts):
#   seedbed contact configs/contact/hertz_mindlin_sliding.yaml --impact 0.5
materials:
  soil: {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
contact:
  pairs:
    - materials: [soil, soil]
      model: hertz_mindlin
      restitution: 0.55
      friction: 0.33
      rolling_friction: 0.15
bodies:
  a: {shape: sphere, radius: 0.005, material: soil}
  b: {shape: sphere, radius: 0.005, material: soil}
motion: sliding.csv
