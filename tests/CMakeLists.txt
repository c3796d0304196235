find_package(Catch2 2 REQUIRED)
include(Catch)

# Catch2's main, compiled once.
add_library(hympo_test_main OBJECT support/main.cpp)
target_link_libraries(hympo_test_main PUBLIC Catch2::Catch2 hympo::hympo)
hympo_target_defaults(hympo_test_main)
target_compile_options(hympo_test_main PRIVATE -O0)  # the runner's speed does not matter; its compile time does

# One precompiled header for the unit tests (Catch2, Eigen, the whole of hympo): parsing them
# is about 3 s of every test's compile, paid once here. Built with the unit tests' flags.
option(HYMPO_TEST_PCH "Precompile Catch2, Eigen and hympo for the unit tests" ON)
if(HYMPO_TEST_PCH)
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/pch_anchor.cpp CONTENT "// the unit tests' precompiled header\n")
  add_library(hympo_test_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/pch_anchor.cpp)
  target_link_libraries(hympo_test_pch PUBLIC Catch2::Catch2 hympo::hympo)
  hympo_target_defaults(hympo_test_pch)
  target_compile_options(hympo_test_pch PRIVATE -O1)
  target_compile_definitions(hympo_test_pch PRIVATE HYMPO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  target_include_directories(hympo_test_pch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_precompile_headers(hympo_test_pch PRIVATE <catch2/catch.hpp> <hympo/hympo.hpp> <Eigen/Core> <vector> <string>)
endif()

# One executable per concept keeps each translation unit small (Eigen templates compile slowly)
# and lets both cores build in parallel.
set(HYMPO_UNIT_TESTS
  rng spaces action gaussian categorical hybrid_distribution
  gemm linear layer_norm activations mlp adam parameters thread_pool
  policy_network q_network no_alloc
  retrace estep replay env normalizer dist_message config_rules dynamic_space masks recording)
# The tests that train or load whole agents share one executable, compiled as two unity
# translation units of four files: each file alone paid about 10 s for the same learner and
# networks.
set(HYMPO_AGENT_TESTS agent loops checkpoint hostile policy meta hw learner learner_threads env_masks)
# Unit tests build at -O1 (about a third less compile time than -O3; no unit test measures
# speed: the benchmarks and experiment programs do, at the build type's level).
# hympo_unit_test(<target> <prefix> <sources>...)
function(hympo_unit_test target prefix)
  add_executable(${target} ${ARGN} $<TARGET_OBJECTS:hympo_test_main>)
  target_link_libraries(${target} PRIVATE hympo::hympo Catch2::Catch2)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${target} PRIVATE HYMPO_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  hympo_target_defaults(${target})
  target_compile_options(${target} PRIVATE -O1)
  if(HYMPO_TEST_PCH AND NOT target STREQUAL "test_no_alloc")  # no_alloc configures Eigen before including it
    target_precompile_headers(${target} REUSE_FROM hympo_test_pch)
  endif()
  catch_discover_tests(${target} TEST_PREFIX "${prefix}: ")
endfunction()
if(HYMPO_SANITIZE MATCHES "thread")
  # The ThreadSanitizer suite: the learner's thread pool, the learner step on it, and both
  # training loops (the threaded one with an actor thread beside a 2-thread learner); the rest
  # of the tests run under ASan+UBSan in the clang suite.
  hympo_unit_test(test_threads threads unit/thread_pool.test.cpp unit/learner_threads.test.cpp unit/loops.test.cpp)
  return()
endif()
foreach(name IN LISTS HYMPO_UNIT_TESTS)
  hympo_unit_test(test_${name} ${name} unit/${name}.test.cpp)
endforeach()
# With a BLAS behind nn::gemm (HYMPO_BLAS): the tests of what a product goes through, in one
# executable that CI's blas suite builds alone (scripts/test): the GEMM itself (and calls from
# four threads at once), the networks' forward and backward passes, the E-step and the
# learner's bit-identity at 1 to 4 threads.
if(HYMPO_BLAS)
  hympo_unit_test(test_blas blas unit/gemm.test.cpp unit/linear.test.cpp unit/mlp.test.cpp unit/q_network.test.cpp
                  unit/policy_network.test.cpp unit/estep.test.cpp unit/learner_threads.test.cpp)
endif()
list(TRANSFORM HYMPO_AGENT_TESTS REPLACE "(.+)" "unit/\\1.test.cpp" OUTPUT_VARIABLE agent_test_sources)
hympo_unit_test(test_agents agents ${agent_test_sources})
set_target_properties(test_agents PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 5)  # two translation units
# Learning checks are hidden Catch2 tests tagged [.slow]: one ctest, labelled "slow"
# (`ctest -LE slow` leaves them out for a quick local run; both CI suites run them).
add_test(NAME "agents: the [.slow] learning checks" COMMAND test_agents "[.slow]")
# COST: ctest starts the longest tests first (a fresh build has no timing history).
set_tests_properties("agents: the [.slow] learning checks" PROPERTIES LABELS slow COST 1000)

# Surrogate translation units: every public header compiles on its own (Catch2's habit).
option(HYMPO_SURROGATE_TUS "Compile every public header on its own" ON)
if(HYMPO_SURROGATE_TUS)
  file(GLOB_RECURSE hympo_headers RELATIVE ${PROJECT_SOURCE_DIR}/include
       CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/hympo/*.hpp)
  if(NOT HYMPO_MPI_FOUND)  # the dist/ headers that include <mpi.h>
    list(REMOVE_ITEM hympo_headers hympo/dist/mpi.hpp hympo/dist/actor.hpp hympo/dist/learner.hpp hympo/dist/train.hpp)
  endif()
  if(NOT TARGET hympo::json)  # the json/ headers that include <nlohmann/json.hpp>
    list(REMOVE_ITEM hympo_headers hympo/json/config.hpp)
  endif()
  set(surrogate_sources "")
  foreach(h IN LISTS hympo_headers)
    string(MAKE_C_IDENTIFIER "${h}" id)
    set(src ${CMAKE_CURRENT_BINARY_DIR}/surrogate/${id}.cpp)
    file(CONFIGURE OUTPUT ${src} CONTENT "#include <${h}>\n#include <${h}>  // and twice: include guards work\n")
    list(APPEND surrogate_sources ${src})
  endforeach()
  # An object library nobody links, checked with -fsyntax-only (cmake/syntax_only.sh): a header
  # must compile alone, and parsing is the test. Without code generation the 79 files take 150
  # CPU-s instead of 172 at -O0 (docs/benchmarks.md, "Build times").
  add_library(hympo_surrogates OBJECT ${surrogate_sources})
  target_link_libraries(hympo_surrogates PRIVATE hympo::hympo $<$<BOOL:${HYMPO_MPI_FOUND}>:MPI::MPI_CXX>
                                                 $<TARGET_NAME_IF_EXISTS:hympo::json>)
  hympo_target_defaults(hympo_surrogates HEADER_ONLY)
  set_target_properties(hympo_surrogates PROPERTIES CXX_COMPILER_LAUNCHER ${PROJECT_SOURCE_DIR}/cmake/syntax_only.sh)
endif()

# Compile-fail tests (Eigen's failtest habit): each file must compile as-is and must fail with
# HYMPO_SHOULD_FAIL_TO_BUILD defined, printing the readable message named in the file's
# first line ("// expect: <regex>").
get_target_property(eigen_includes Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
file(GLOB compile_fail_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/*.cpp)
foreach(src IN LISTS compile_fail_sources)
  get_filename_component(name ${src} NAME_WE)
  file(STRINGS ${src} first_line LIMIT_COUNT 1)
  string(REGEX REPLACE "^// expect: " "" expected "${first_line}")
  set(cmd ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only -I${PROJECT_SOURCE_DIR}/include)
  foreach(inc IN LISTS eigen_includes)
    list(APPEND cmd -I${inc})
  endforeach()
  add_test(NAME "compile_fail: ${name} compiles without the flag" COMMAND ${cmd} ${src})
  add_test(NAME "compile_fail: ${name} fails readably" COMMAND ${cmd} -DHYMPO_SHOULD_FAIL_TO_BUILD ${src})
  set_tests_properties("compile_fail: ${name} fails readably" PROPERTIES PASS_REGULAR_EXPRESSION "${expected}")
endforeach()

# Consumer tests: a tiny program uses hympo (a) through find_package after cmake --install,
# (b) through add_subdirectory, (c) by copying include/ and compiling with -I only.
option(HYMPO_CONSUMER_TESTS "Run the consumer (install / add_subdirectory / copy) tests" ON)
if(HYMPO_CONSUMER_TESTS)
  set(consumer_dir ${CMAKE_CURRENT_BINARY_DIR}/consumer)
  add_test(NAME "consumer: install into a temporary prefix"
           COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${consumer_dir}/prefix)
  set_tests_properties("consumer: install into a temporary prefix" PROPERTIES FIXTURES_SETUP hympo_installed)
  add_test(NAME "consumer: find_package(hympo)"
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer/find_package
                   -DBINARY=${consumer_dir}/find_package -DPREFIX=${consumer_dir}/prefix
                   -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/build_and_run.cmake)
  set_tests_properties("consumer: find_package(hympo)" PROPERTIES FIXTURES_REQUIRED hympo_installed)
  add_test(NAME "consumer: add_subdirectory"
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer/add_subdirectory
                   -DBINARY=${consumer_dir}/add_subdirectory -DHYMPO_DIR=${PROJECT_SOURCE_DIR}
                   -DCXX=${CMAKE_CXX_COMPILER} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/build_and_run.cmake)
  list(GET eigen_includes 0 eigen_include)
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    add_test(NAME "consumer: kernels compiled for another -march than the program fail to link, naming it"
             COMMAND ${CMAKE_COMMAND} -DHYMPO_SOURCE=${PROJECT_SOURCE_DIR} -DEIGEN_INCLUDE=${eigen_include}
                     -DWORK=${consumer_dir}/kernels_mismatch -DCXX=${CMAKE_CXX_COMPILER}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/kernels_mismatch.cmake)
  endif()
  add_test(NAME "consumer: with the compiled part a program only references the cold functions, header-only it defines them"
           COMMAND ${CMAKE_COMMAND} -DHYMPO_SOURCE=${PROJECT_SOURCE_DIR} -DEIGEN_INCLUDE=${eigen_include}
                   -DWORK=${consumer_dir}/kernels_linkage -DCXX=${CMAKE_CXX_COMPILER} -DNM=${CMAKE_NM}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/kernels_linkage.cmake)
  add_test(NAME "consumer: copy include/ and compile with -I only"
           COMMAND ${CMAKE_COMMAND} -DHYMPO_INCLUDE=${PROJECT_SOURCE_DIR}/include -DEIGEN_INCLUDE=${eigen_include}
                   -DWORK=${consumer_dir}/copy -DCXX=${CMAKE_CXX_COMPILER}
                   -DMAIN=${CMAKE_CURRENT_SOURCE_DIR}/consumer/newcomer.cpp
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/copy_and_compile.cmake)
endif()

# The code snippets of docs/*.md are compiled and run (each ```cpp block is a whole program).
# Blocks are cut out with string(FIND)/SUBSTRING, not regex lists: code holds ';' and '[]',
# which CMake's list splitting would mangle.
option(HYMPO_DOC_TESTS "Compile and run the code blocks of docs/*.md" ON)
set(doc_pages "")
set(doc_sources "")
set(doc_declarations "")
set(doc_table "")
if(HYMPO_DOC_TESTS)
  file(GLOB doc_pages CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
  # The reference (design.md) shows declarations and fragments, not programs.
  list(FILTER doc_pages EXCLUDE REGEX "/design\\.md$")
endif()
foreach(page IN LISTS doc_pages)
  get_filename_component(page_name ${page} NAME_WE)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${page})  # an edited page re-cuts its snippets
  file(READ ${page} text)
  set(i 0)
  while(TRUE)
    string(FIND "${text}" "```cpp\n" start)
    if(start EQUAL -1)
      break()
    endif()
    math(EXPR start "${start} + 7")
    string(SUBSTRING "${text}" ${start} -1 text)
    string(FIND "${text}" "\n```" stop)
    if(stop EQUAL -1)
      message(FATAL_ERROR "${page}: unterminated ```cpp block")
    endif()
    math(EXPR stop "${stop} + 1")
    string(SUBSTRING "${text}" 0 ${stop} code)
    string(SUBSTRING "${text}" ${stop} -1 text)
    string(MAKE_C_IDENTIFIER "doc_${page_name}_${i}" target)
    # The snippet as it would be its own program, but in a namespace of its own with main()
    # renamed, so that all snippets share one executable (unity-built: each snippet file alone
    # parses hympo.hpp and instantiates the same learners again). Its #include lines stay
    # outside the namespace.
    string(REGEX MATCHALL "#include [^\n]*" includes "${code}")
    string(REGEX REPLACE "#include [^\n]*\n" "" body "${code}")
    string(FIND "${body}" "int main() {" has_main)
    if(has_main EQUAL -1)
      message(FATAL_ERROR "${page}: ```cpp block ${i} has no `int main() {`")
    endif()
    string(REPLACE "int main() {" "int snippet_main() {" body "${body}")
    list(JOIN includes "\n" includes)
    file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/docs/${target}.cpp
         CONTENT "${includes}\nnamespace ${target} {\n${body}}  // namespace ${target}\n" @ONLY)
    list(APPEND doc_sources ${CMAKE_CURRENT_BINARY_DIR}/docs/${target}.cpp)
    string(APPEND doc_declarations "namespace ${target} { int snippet_main(); }\n")
    string(APPEND doc_table "    {\"${target}\", &${target}::snippet_main},\n")
    add_test(NAME "docs: ${page_name}.md snippet ${i}" COMMAND doc_snippets ${target})
    math(EXPR i "${i} + 1")
  endwhile()
endforeach()
if(doc_sources)
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/docs/doc_snippets_main.cpp CONTENT
"// Runs the docs snippet named by argv[1] (generated by tests/CMakeLists.txt).
#include <cstdio>
#include <cstring>
${doc_declarations}
int main(int argc, char** argv) {
  struct Entry { const char* name; int (*run)(); };
  static const Entry entries[] = {
${doc_table}  };
  for (const Entry& e : entries)
    if (argc == 2 && std::strcmp(argv[1], e.name) == 0) return e.run();
  std::fprintf(stderr, \"usage: doc_snippets <snippet>\\n\");
  return 2;
}
" @ONLY)
  add_executable(doc_snippets ${CMAKE_CURRENT_BINARY_DIR}/docs/doc_snippets_main.cpp ${doc_sources})
  set_target_properties(doc_snippets PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
  target_link_libraries(doc_snippets PRIVATE hympo::hympo)
  hympo_target_defaults(doc_snippets)
  target_compile_options(doc_snippets PRIVATE -O1)  # a snippet is a test: it runs in a moment
endif()

# A program shown on a docs page (```cpp <path>) is the file itself.
add_test(NAME "docs: every program a page shows (```cpp <path>) is that file exactly"
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_doc_files.cmake)
# The configuration reference is printed from the field rules: stale, this test fails; the
# target config_reference rewrites the page.
add_executable(hympo_config_reference tools/config_reference.cpp)
target_link_libraries(hympo_config_reference PRIVATE hympo::hympo)
hympo_target_defaults(hympo_config_reference)
target_compile_options(hympo_config_reference PRIVATE -O0)
add_test(NAME "docs: docs/configuration.md is the reference printed from the field rules"
         COMMAND hympo_config_reference --check ${PROJECT_SOURCE_DIR}/docs/configuration.md)
add_custom_target(config_reference COMMAND hympo_config_reference --write ${PROJECT_SOURCE_DIR}/docs/configuration.md
                  COMMENT "Rewriting docs/configuration.md from the field rules")
# The result pages' manifest of committed policies (docs/results/checks.json): every policy file
# is checked or says why not, and every figure it expects appears in its page. The evaluations
# themselves run in scripts/check-results (minutes), not here.
find_program(HYMPO_PYTHON3 python3)
if(HYMPO_PYTHON3)
  add_test(NAME "docs: docs/results/checks.json lists every committed policy with figures its page prints"
           COMMAND ${HYMPO_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/check_results.py --lint)
  # The peg claims' exact one-sided test (scripts/peg_claims.py) against Mann-Whitney's table.
  add_test(NAME "docs: scripts/peg_claims.py's exact test gives Mann-Whitney's p for 5 against 5, ties included"
           COMMAND ${HYMPO_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/peg_claims.py --self-test)
endif()
# The layer order of docs/design.md (no include runs upward) and the file length limit.
add_test(NAME "meta: every include follows the layer order (include/, tasks/, experiments/, examples/, python/), no file over 350 lines"
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layers.cmake)

# The sources follow .clang-format (a check; the gcc suite runs it). clang-format 14 is the one
# whose output the tree is formatted with.
find_program(HYMPO_CLANG_FORMAT NAMES clang-format-14 clang-format)
option(HYMPO_FORMAT_CHECK "Check that every source follows .clang-format" ON)
if(HYMPO_FORMAT_CHECK AND HYMPO_CLANG_FORMAT)
  add_test(NAME "meta: every source follows .clang-format"
           COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DCLANG_FORMAT=${HYMPO_CLANG_FORMAT}
                   -P ${PROJECT_SOURCE_DIR}/cmake/check_format.cmake)
endif()

# Test case names must not contain ';' (see the script).
add_test(NAME "meta: no test case name holds a ';'"
         COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_test_names.cmake)

# libFuzzer targets (clang only): the checkpoint loader, the policy loader and the robot
# bridge's packet parser, with AddressSanitizer and UndefinedBehaviorSanitizer. Each runs for
# HYMPO_FUZZ_SECONDS from a seed corpus written by hympo_fuzz_seeds; a crash, a sanitizer
# report or a leak fails the test.
include(CheckCXXSourceCompiles)
set(hympo_fuzz_default OFF)
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
  check_cxx_source_compiles("#include <cstddef>
#include <cstdint>
extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }" HYMPO_HAVE_LIBFUZZER)
  unset(CMAKE_REQUIRED_FLAGS)
  if(HYMPO_HAVE_LIBFUZZER)
    set(hympo_fuzz_default ON)
  endif()
endif()
option(HYMPO_FUZZ "Build the libFuzzer targets and run them for HYMPO_FUZZ_SECONDS each (clang)" ${hympo_fuzz_default})
set(HYMPO_FUZZ_SECONDS 30 CACHE STRING "Seconds each fuzz target runs in ctest")
# hympo_add_fuzz_target(<name> <source> <corpus> <fixture>): fuzz_<name> runs for
# HYMPO_FUZZ_SECONDS on <corpus>, written by the test that sets up <fixture>.
function(hympo_add_fuzz_target name source corpus fixture)
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE hympo::hympo)
  hympo_target_defaults(fuzz_${name})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -O1 -g)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  add_test(NAME "fuzz: ${name} for ${HYMPO_FUZZ_SECONDS} s, no crash, no sanitizer report"
           COMMAND fuzz_${name} -max_total_time=${HYMPO_FUZZ_SECONDS} -rss_limit_mb=2048 -timeout=10
                   -print_final_stats=1 ${corpus})
  set_tests_properties("fuzz: ${name} for ${HYMPO_FUZZ_SECONDS} s, no crash, no sanitizer report" PROPERTIES
                       FIXTURES_REQUIRED ${fixture} TIMEOUT 600 COST 500)
endfunction()
if(HYMPO_FUZZ)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/fuzz_corpus)
  # make_seeds writes the checkpoint and policy corpora (a real agent's files).
  add_executable(hympo_fuzz_seeds fuzz/make_seeds.cpp)
  target_link_libraries(hympo_fuzz_seeds PRIVATE hympo::hympo)
  target_include_directories(hympo_fuzz_seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  hympo_target_defaults(hympo_fuzz_seeds)
  add_test(NAME "fuzz: write the checkpoint and policy seed corpora" COMMAND hympo_fuzz_seeds ${corpus})
  set_tests_properties("fuzz: write the checkpoint and policy seed corpora" PROPERTIES FIXTURES_SETUP fuzz_seeds)
  foreach(target checkpoint policy)
    hympo_add_fuzz_target(${target} fuzz/${target}.fuzz.cpp ${corpus}/${target} fuzz_seeds)
  endforeach()
  # The robot bridge's packet parser: its fuzz target and seed writer live with the example
  # (experiments/hardware), registered here so that a suite without the examples still runs it.
  add_executable(hympo_udp_fuzz_seeds ${PROJECT_SOURCE_DIR}/experiments/hardware/udp_fuzz_seeds.cpp)
  target_link_libraries(hympo_udp_fuzz_seeds PRIVATE hympo::hympo)
  hympo_target_defaults(hympo_udp_fuzz_seeds)
  add_test(NAME "fuzz: write the udp_packet seed corpus" COMMAND hympo_udp_fuzz_seeds ${corpus}/udp_packet)
  set_tests_properties("fuzz: write the udp_packet seed corpus" PROPERTIES FIXTURES_SETUP fuzz_seeds_udp)
  hympo_add_fuzz_target(udp_packet ${PROJECT_SOURCE_DIR}/experiments/hardware/udp_packet.fuzz.cpp ${corpus}/udp_packet
                        fuzz_seeds_udp)
endif()
