# Sources of seedbed::io.
target_sources(seedbed PRIVATE atomic_file.cc csv.cc h5.cc h5md.cc xdmf.cc)
target_sources(seedbed PRIVATE checkpoint.cc)
target_sources(seedbed PRIVATE snapshot.cc)
