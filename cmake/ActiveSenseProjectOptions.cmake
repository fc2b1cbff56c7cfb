# Flags for the project's own targets (tests, examples, benchmarks, adapters), never forced on
# consumers of the library: they link activesense_project_options privately.
add_library(activesense_project_options INTERFACE)
target_compile_options(activesense_project_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Woverloaded-virtual -Wcast-align
  -Wnull-dereference -Wimplicit-fallthrough -Wmisleading-indentation)
if(ACTIVESENSE_WARNINGS_AS_ERRORS)
  target_compile_options(activesense_project_options INTERFACE -Werror)
endif()
if(ACTIVESENSE_SANITIZE)
  # A target whose property ACTIVESENSE_UNINSTRUMENTED is on compiles without instrumentation
  # (the header checks, which test compiling and linking); it still links the runtimes.
  set(_activesense_sanitizers -fsanitize=address$<COMMA>undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_compile_options(activesense_project_options INTERFACE
    "$<$<NOT:$<BOOL:$<TARGET_PROPERTY:ACTIVESENSE_UNINSTRUMENTED>>>:${_activesense_sanitizers}>")
  target_link_options(activesense_project_options INTERFACE ${_activesense_sanitizers})
  # GCC's flow analysis under -fsanitize reports false maybe-uninitialized positives in
  # libstdc++'s <regex> (used by Catch2); the Release build keeps the warning on.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(activesense_project_options INTERFACE -Wno-maybe-uninitialized)
  endif()
endif()
# libFuzzer's coverage instrumentation goes only on the fuzz targets and the adapter libraries
# they link (tests/fuzz/CMakeLists.txt): the tests have no use for it.
