# ctest: an exported controller compiles on its own, as the brief of
# `rlfj export` promises (docs/deployment.md). In a scratch copy of the export
# folder, with no include path:
#   - <base>.cpp with -std=c++17 -Wall -Wextra -Werror -pedantic -fno-exceptions -fno-rtti;
#   - <base>.hpp included by a C++17 file, same flags;
#   - <base>.h in a C99 program (-Wall -Wextra -Werror -pedantic) that runs a
#     loop, linked by the C compiler against the object and libm only;
#   - the object's undefined symbols are libm's alone (no allocation, no
#     exceptions, no I/O, no C++ runtime).
# Usage: cmake -DDIR= -DBASE= -DCXX= -DCC= -DNM= -DWORK= -DLOOP= -P export_compile_check.cmake
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
foreach(ext h hpp cpp)
  file(COPY ${DIR}/${BASE}.${ext} DESTINATION ${WORK})
endforeach()
string(TOUPPER "rlfj_${BASE}" M)
file(READ ${LOOP} loop)
string(REPLACE "%BASE%" "${BASE}" loop "${loop}")
string(REPLACE "%P%" "rlfj_${BASE}" loop "${loop}")
string(REPLACE "%M%" "${M}" loop "${loop}")
file(WRITE ${WORK}/loop.c "${loop}")
file(WRITE ${WORK}/check_hpp.cc "#include \"${BASE}.hpp\"\nint main() { return 0; }\n")

function(run what)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${ARGN}\n${out}${err}")
  endif()
  set(RUN_OUTPUT "${out}" PARENT_SCOPE)
endfunction()

set(flags -Wall -Wextra -Werror -pedantic)
run("C++17 compile of ${BASE}.cpp" ${CXX} -std=c++17 ${flags} -fno-exceptions -fno-rtti -O2 -c ${BASE}.cpp -o ${BASE}.o)
run("C++17 compile of ${BASE}.hpp" ${CXX} -std=c++17 ${flags} -fno-exceptions -fno-rtti -fsyntax-only check_hpp.cc)
run("C99 compile of a loop over ${BASE}.h" ${CC} -std=c99 ${flags} -O2 -c loop.c -o loop.o)
run("C link against ${BASE}.o and libm" ${CC} loop.o ${BASE}.o -lm -o loop)
run("the C loop" ${WORK}/loop)
run("nm" ${NM} -u ${BASE}.o)
string(REPLACE "\n" ";" lines "${RUN_OUTPUT}")
set(allowed "^(sin|cos|tan|sinh|cosh|tanh|asin|acos|atan|atan2|exp|expm1|log|sqrt|pow|fabs|sincos)$")
foreach(line ${lines})
  string(STRIP "${line}" line)
  string(REGEX REPLACE "^U +" "" symbol "${line}")
  if(symbol STREQUAL "")
    continue()
  endif()
  if(NOT symbol MATCHES "${allowed}")
    message(FATAL_ERROR "${BASE}.o needs '${symbol}', which is not a libm function")
  endif()
endforeach()
message(STATUS "${BASE}: compiles as C++17 and C99 on its own, needs libm only")
