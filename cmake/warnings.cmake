add_library(whitted_warnings INTERFACE)
target_compile_options(whitted_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual
  -Wnull-dereference -Wimplicit-fallthrough)
if(WHITTED_WERROR)
  target_compile_options(whitted_warnings INTERFACE -Werror)
endif()

add_library(whitted_sanitizers INTERFACE)
if(WHITTED_SANITIZE)
  list(JOIN WHITTED_SANITIZE "," _whitted_san)
  target_compile_options(whitted_sanitizers INTERFACE -fsanitize=${_whitted_san} -fno-omit-frame-pointer
                                                      -fno-sanitize-recover=all)
  target_link_options(whitted_sanitizers INTERFACE -fsanitize=${_whitted_san})
endif()
