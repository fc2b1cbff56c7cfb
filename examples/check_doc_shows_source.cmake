# ctest "examples: <doc> shows <source> as it is": the Markdown file DOC has a ```cpp block that
# is SOURCE from its first #include line on, so the example in the documentation is one that
# compiles. -DDOC, -DSOURCE.
file(READ "${SOURCE}" source)
string(FIND "${source}" "#include" from)
string(SUBSTRING "${source}" ${from} -1 code)
file(READ "${DOC}" doc)
string(FIND "${doc}" "```cpp\n${code}```" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${DOC} does not show ${SOURCE} (from its first #include) in a ```cpp block")
endif()
