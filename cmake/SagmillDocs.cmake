# API documentation: `cmake --build build --target docs` runs Doxygen over the public
# headers (include/sagmill/**, plus the generated version.hpp) with README.md as the main
# page and docs/*.md as related pages. Everything lands in the build tree:
#   <build>/docs/api/html/index.html    the HTML
#   <build>/docs/doxygen-warnings.log   Doxygen's warnings (empty when clean)
# Doxygen is optional: without it there is no `docs` target, only a status message.
find_package(Doxygen QUIET)
if(NOT DOXYGEN_FOUND)
  message(STATUS "Doxygen not found: no 'docs' target (apt-get install doxygen)")
  return()
endif()

set(SAGMILL_DOCS_DIR "${PROJECT_BINARY_DIR}/docs")
set(DOXYGEN_PROJECT_NAME "sagmill")
set(DOXYGEN_PROJECT_NUMBER "${PROJECT_VERSION}")
set(DOXYGEN_PROJECT_BRIEF "${PROJECT_DESCRIPTION}")
set(DOXYGEN_OUTPUT_DIRECTORY "${SAGMILL_DOCS_DIR}/api")
set(DOXYGEN_WARN_LOGFILE "${SAGMILL_DOCS_DIR}/doxygen-warnings.log")
set(DOXYGEN_GENERATE_HTML YES)
set(DOXYGEN_GENERATE_LATEX NO)
# Show includes as users write them: "sagmill/dem/drum/mill.hpp".
set(DOXYGEN_FULL_PATH_NAMES YES)
set(DOXYGEN_STRIP_FROM_PATH "${PROJECT_SOURCE_DIR}/include" "${SAGMILL_GENERATED_INCLUDE_DIR}"
  "${PROJECT_SOURCE_DIR}")
set(DOXYGEN_STRIP_FROM_INC_PATH "${PROJECT_SOURCE_DIR}/include" "${SAGMILL_GENERATED_INCLUDE_DIR}")
# Many members are self-explanatory and carry no comment: list them all, and keep the
# warnings for comments that are wrong rather than missing.
set(DOXYGEN_EXTRACT_ALL YES)
set(DOXYGEN_EXTRACT_STATIC YES)
set(DOXYGEN_WARN_IF_UNDOCUMENTED NO)
set(DOXYGEN_EXCLUDE_SYMBOLS "detail" "*::detail::*")
# The headers use /// line comments; the first sentence is the brief.
set(DOXYGEN_JAVADOC_AUTOBRIEF YES)
set(DOXYGEN_QT_AUTOBRIEF YES)
set(DOXYGEN_MARKDOWN_SUPPORT YES)
set(DOXYGEN_USE_MDFILE_AS_MAINPAGE "${PROJECT_SOURCE_DIR}/README.md")
set(DOXYGEN_IMAGE_PATH "${PROJECT_SOURCE_DIR}/docs/images")
set(DOXYGEN_FILE_PATTERNS "*.hpp" "*.md")
set(DOXYGEN_RECURSIVE YES)
set(DOXYGEN_SOURCE_BROWSER YES)
set(DOXYGEN_HAVE_DOT NO)
set(DOXYGEN_QUIET YES)
set(DOXYGEN_HTML_TIMESTAMP NO)

file(GLOB _sagmill_doc_pages "${PROJECT_SOURCE_DIR}/docs/*.md")
doxygen_add_docs(docs
  "${PROJECT_SOURCE_DIR}/README.md"
  ${_sagmill_doc_pages}
  "${PROJECT_SOURCE_DIR}/include/sagmill"
  "${SAGMILL_GENERATED_INCLUDE_DIR}/sagmill/version.hpp"
  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  COMMENT "Doxygen: API documentation into ${SAGMILL_DOCS_DIR}/api/html")
message(STATUS "Doxygen ${DOXYGEN_VERSION}: 'docs' target writes ${SAGMILL_DOCS_DIR}/api/html")
