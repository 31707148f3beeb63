// LeakSanitizer suppressions for the plot tests: fontconfig/pango/cairo keep process-wide caches
// and PLplot's driver loader (libltdl) keeps the loaded module list; none of these is freed before
// exit, by design. Our own allocations are not suppressed.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libfontconfig.so\n"
         "leak:libltdl.so\n"
         "leak:libpango\n"
         "leak:libcairo.so\n"
         "leak:libglib-2.0.so\n"
         "leak:libgobject-2.0.so\n"
         "leak:libharfbuzz.so\n"
         "leak:libfreetype.so\n";
}
