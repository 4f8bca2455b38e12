# Sources of seedbed::particles.
target_sources(seedbed PRIVATE particle_store.cc)
target_sources(seedbed PRIVATE clump_template.cc mass_properties.cc size_distribution.cc)

# The default clump templates are data (data/templates/fragment_soil.yaml) compiled into the
# library, so the binary needs no data files at run time.
set(SEEDBED_FRAGMENT_SOIL ${CMAKE_SOURCE_DIR}/data/templates/fragment_soil.yaml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SEEDBED_FRAGMENT_SOIL})
file(READ ${SEEDBED_FRAGMENT_SOIL} SEEDBED_FRAGMENT_SOIL_YAML)
configure_file(fragment_soil_yaml.cc.in
               ${CMAKE_BINARY_DIR}/generated/seedbed/particles/fragment_soil_yaml.cc @ONLY)
target_sources(seedbed PRIVATE ${CMAKE_BINARY_DIR}/generated/seedbed/particles/fragment_soil_yaml.cc)
