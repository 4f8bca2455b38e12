# Two 10 mm soil spheres with the paper's EEPA parameters (SPEC sections 2-3), driven through
# eepa_cycle.csv:   seedbed contact configs/contact/eepa_soil_spheres.yaml --plot eepa.png
# or colliding:     seedbed contact configs/contact/eepa_soil_spheres.yaml --impact 0.5
materials:
  soil: {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
contact:
  pairs:
    - materials: [soil, soil]
      model: eepa
      restitution: 0.55
      friction: 0.33
      rolling_friction: 0.15
      params:
        pull_off_force: 0              # f0 [N]
        surface_energy: 30             # dgamma [J/m^2]
        plasticity_ratio: 0.7          # lambda_p [-]
        slope_exponent: 1.5            # n [-]
        adhesion_exponent: 5           # chi [-]
        tangential_stiffness_multiplier: 0.2857   # xi_tm [-]
bodies:
  a: {shape: sphere, radius: 0.005, material: soil}
  b: {shape: sphere, radius: 0.005, material: soil}
motion: eepa_cycle.csv
