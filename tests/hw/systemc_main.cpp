// libsystemc expects the program to define sc_main; these tests only use its fixed-point
// types, never its simulator, so it is never called (GoogleTest's main runs the tests).
extern "C" int sc_main(int, char**) { return 0; }
