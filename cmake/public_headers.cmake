# The public headers of the installed package (docs/library.md, "Public and internal
# headers"): every header under include/aerofit/, included as "aerofit/<folder>/<name>"
# (<aerofit/...> from a user's program). They are what a user's program includes, the
# jobs (jobs/) and the data/ readers and structs they take, with every header of ours
# these include in turn; the templated forward model, the integrators and the
# estimators' residuals are not among them (a consumer that fits sees no Jet
# template). The others are internal and stay beside their sources, as Ceres keeps
# internal/ apart from include/. tests/public_headers.cmake (ctest
# public_headers.closed) fails when a public header includes an internal one.
file(GLOB_RECURSE AEROFIT_PUBLIC_HEADERS RELATIVE ${CMAKE_CURRENT_LIST_DIR}/../include
     ${CMAKE_CURRENT_LIST_DIR}/../include/aerofit/*.hpp)
list(SORT AEROFIT_PUBLIC_HEADERS)
