# Format check (label "lint"): clang-format --dry-run --Werror over the tracked C++ sources, the
# same files as ./skein lint (tests/fixtures/ excluded). Skipped without clang-format or a git checkout.
find_program(SKEIN_CLANG_FORMAT NAMES clang-format-14 clang-format)
find_package(Git QUIET)
if(SKEIN_CLANG_FORMAT AND GIT_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git")
  add_test(NAME lint.format
           COMMAND bash -c "set -o pipefail; \"$1\" ls-files -z -- '*.cpp' '*.hpp' ':(exclude)tests/fixtures/' | xargs -0 -r \"$2\" --dry-run --Werror --style=file"
                   lint.format "${GIT_EXECUTABLE}" "${SKEIN_CLANG_FORMAT}"
           WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
  set_tests_properties(lint.format PROPERTIES LABELS "lint" TIMEOUT 120)
endif()
