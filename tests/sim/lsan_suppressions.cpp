// Mesa's OSMesa (libOSMesa 22.3) keeps about 500 bytes per destroyed offscreen context; they are not
// libdomo's to free. Under the asan preset LeakSanitizer would fail every rendering test, so the
// sim test binary suppresses leaks whose allocation stack is inside libOSMesa (and only those).
// Without a sanitizer this function is never called.
extern "C" const char* __lsan_default_suppressions();
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
