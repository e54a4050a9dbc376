# web/: mien's face in the browser.
if(EMSCRIPTEN)
  return()
endif()
