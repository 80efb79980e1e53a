// The object that carries the test programs' shared precompiled header
// (tests/CMakeLists.txt, aerofit_test_pch); it defines nothing.
