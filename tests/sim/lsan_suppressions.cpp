// Mesa's OSMesa (libOSMesa 22.3) keeps a few hundred bytes per offscreen context and per process;
// they are not libdomo's to free (measured in docs/reliability.md "Sanitizers"). `ctest --preset
// asan` suppresses them for every test program with tests/lsan.supp; this default suppression
// does the same for the sim test binary when it is run directly, and only for allocation stacks
// inside libOSMesa. Without a sanitizer this function is never called.
extern "C" const char* __lsan_default_suppressions();
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
