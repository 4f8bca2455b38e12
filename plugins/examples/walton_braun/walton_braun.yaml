# Loads the example plugin built in ./build (see CMakeLists.txt) and drives it through the EEPA
# cycle of configs/contact:
#   seedbed contact plugins/examples/walton_braun/walton_braun.yaml --plot wb.png
materials:
  soil: {density: 2600, shear_modulus: 1.0e6, poisson_ratio: 0.28}
contact:
  plugins: [build/walton_braun.so]
  pairs:
    - materials: [soil, soil]
      model: walton_braun
      params: {loading_stiffness: 2000, unloading_stiffness: 6000}
bodies:
  a: {shape: sphere, radius: 0.005, material: soil}
  b: {shape: sphere, radius: 0.005, material: soil}
motion: ../../../configs/contact/eepa_cycle.csv
