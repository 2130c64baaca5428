# Driver for the docs.readme_example test (cmake -P): the README quotes the example the
# install test builds and runs, verbatim (between its ```cpp fence and the closing fence).
file(READ ${README} readme)
file(READ ${EXAMPLE} example)
string(FIND "${readme}" "```cpp\n${example}```" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${README} does not quote ${EXAMPLE} verbatim in a ```cpp block")
endif()
