# Warnings are errors in project code. Generated code (fastddsgen, protoc) is built in its
# own targets without these flags; system headers come in as -isystem and stay quiet.
function(argus_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wnon-virtual-dtor
    -Woverloaded-virtual -Wformat=2 -Werror)
  if(ARGUS_FUZZ)
    # The fuzz build is clang, the project's compiler is gcc: clang's -Wconversion also means
    # -Wsign-conversion, which gcc (C++) leaves out. Keep the gcc meaning.
    target_compile_options(${target} PRIVATE -Wno-sign-conversion)
  endif()
endfunction()
