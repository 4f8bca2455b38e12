// A shared library that is not a seedbed plugin: it exports no entry point.
extern "C" __attribute__((visibility("default"))) int not_a_seedbed_plugin() { return 7; }
