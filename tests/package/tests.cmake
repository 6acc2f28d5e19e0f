# The installed package (tests/package/embed_test.py): cmake --install into a temporary prefix,
# and cpack's .deb (its listing, control fields and dependencies, then unpacked), each used as
# a prefix to build examples/embed from its installed copy and run it against staygo advise.
# Not in the sanitizer builds: the example links the library uninstrumented.
foreach(mode install deb)
  add_test(NAME package.embed_${mode}
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/package/embed_test.py ${mode}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(package.embed_${mode} PROPERTIES TIMEOUT 600 LABELS "package;no_sanitizer")
endforeach()
