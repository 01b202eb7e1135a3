# Writes OUT, a C++ source holding the text of every generated controller
# header (generated/<robot>/psfb.hpp, ofb.hpp) and its robot's meta.json, so
# that `rlfj export` emits from exactly the code this build compiled.
# Usage: cmake -DGENERATED=<dir> -DOUT=<file.cc> -P embed_controllers.cmake
set(delim "rlfj_embed")
file(GLOB metas ${GENERATED}/*/meta.json)
list(SORT metas)
set(body "")
foreach(meta ${metas})
  get_filename_component(dir ${meta} DIRECTORY)
  get_filename_component(robot ${dir} NAME)
  foreach(kind psfb ofb)
    if(EXISTS ${dir}/${kind}.hpp)
      file(READ ${dir}/${kind}.hpp header)
      file(READ ${meta} meta_text)
      foreach(text header meta_text)
        string(FIND "${${text}}" ")${delim}\"" clash)
        if(NOT clash EQUAL -1)
          message(FATAL_ERROR "${dir}: contains the raw-string delimiter ${delim}")
        endif()
      endforeach()
      string(APPEND body "    {\"${robot}\", \"${kind}\", R\"${delim}(${header})${delim}\",\n"
                         "     R\"${delim}(${meta_text})${delim}\"},\n")
    endif()
  endforeach()
endforeach()
string(CONCAT text "// written by deploy/embed_controllers.cmake at build time — do not edit\n"
         "#include \"deploy/controller_sources.h\"\n\nnamespace rlfj::deploy {\n\n"
         "const std::vector<ControllerSource>& ControllerSources() {\n"
         "  static const std::vector<ControllerSource> sources = {\n${body}  };\n"
         "  return sources;\n}\n\n}  // namespace rlfj::deploy\n")
# Rewrite only on change, so that an unrelated regeneration does not rebuild.
if(EXISTS ${OUT})
  file(READ ${OUT} old)
  if(old STREQUAL text)
    return()
  endif()
endif()
file(WRITE ${OUT} "${text}")
