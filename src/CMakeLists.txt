add_subdirectory(seedbed)
