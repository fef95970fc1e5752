# Build-time plumbing: each target's sources are compiled in up to four object libraries,
# one per weight of LibTorch header they reach, each with the precompiled header of its
# weight. One PCH for everything would cost more than it saves: loading the 570 MB
# <torch/torch.h> PCH takes ~6 s and slows overload resolution in sources that never
# needed LibTorch (measured in docs/benchmarks.md, "Build times").
#   nn:     reaches <torch/...> (modules, optimizers)        PCH <torch/torch.h>
#   aten:   reaches <ATen/ATen.h> / <ATen/Functions.h>        PCH <ATen/ATen.h>
#   tensor: reaches only <ATen/core/Tensor.h> and the like    PCH <ATen/core/Tensor.h>
#   plain:  no LibTorch header                                no PCH
# The weight follows the project's own quoted includes transitively (resolved against the
# including file's folder, then src/).

set(GAMMA_WEIGHTS plain tensor aten nn)

function(gamma_weight file out)
  get_property(known GLOBAL PROPERTY "GAMMA_WEIGHT:${file}" SET)
  if(known)
    get_property(w GLOBAL PROPERTY "GAMMA_WEIGHT:${file}")
    set(${out} ${w} PARENT_SCOPE)
    return()
  endif()
  set_property(GLOBAL PROPERTY "GAMMA_WEIGHT:${file}" 0)  # include cycles end here
  file(STRINGS ${file} lines REGEX "^[ \t]*#[ \t]*include")
  get_filename_component(dir ${file} DIRECTORY)
  set(w 0)
  foreach(l IN LISTS lines)
    set(lw 0)
    if(l MATCHES "<torch/")
      set(lw 3)
    elseif(l MATCHES "<ATen/ATen.h>|<ATen/Functions.h>|<ATen/NativeFunctions.h>")
      set(lw 2)
    elseif(l MATCHES "<(ATen|c10)/")
      set(lw 1)
    elseif(l MATCHES "\"([^\"]+)\"")
      set(inc ${CMAKE_MATCH_1})
      foreach(base ${dir} ${CMAKE_SOURCE_DIR}/src)
        if(EXISTS ${base}/${inc})
          gamma_weight(${base}/${inc} lw)
          break()
        endif()
      endforeach()
    endif()
    if(lw GREATER w)
      set(w ${lw})
    endif()
  endforeach()
  set_property(GLOBAL PROPERTY "GAMMA_WEIGHT:${file}" ${w})
  set(${out} ${w} PARENT_SCOPE)
endfunction()

# gamma_add_sources(TARGET SOURCES s... LIBS l... [OPTIONS o...] [DEFINITIONS d...]
#                   [PCH_FROM other_target])
# Compiles SOURCES into TARGET through per-weight object libraries that use LIBS' usage
# requirements. PCH_FROM reuses another target's precompiled headers (same flags).
function(gamma_add_sources target)
  cmake_parse_arguments(A "" "PCH_FROM" "SOURCES;LIBS;OPTIONS;DEFINITIONS" ${ARGN})
  foreach(s IN LISTS A_SOURCES)
    gamma_weight(${s} w)
    list(GET GAMMA_WEIGHTS ${w} name)
    list(APPEND srcs_${name} ${s})
  endforeach()
  set(pch_nn <torch/torch.h>)
  set(pch_aten <ATen/ATen.h>)
  set(pch_tensor <ATen/core/Tensor.h>)
  foreach(name IN LISTS GAMMA_WEIGHTS)
    if(NOT srcs_${name})
      continue()
    endif()
    set(obj ${target}_${name})
    add_library(${obj} OBJECT ${srcs_${name}})
    target_link_libraries(${obj} PRIVATE ${A_LIBS})
    target_compile_options(${obj} PRIVATE ${A_OPTIONS})
    target_compile_definitions(${obj} PRIVATE ${A_DEFINITIONS})
    if(NOT GAMMA_NO_PCH AND NOT name STREQUAL "plain")
      if(A_PCH_FROM AND TARGET ${A_PCH_FROM}_${name})
        target_precompile_headers(${obj} REUSE_FROM ${A_PCH_FROM}_${name})
      else()
        target_precompile_headers(${obj} PRIVATE ${pch_${name}})
      endif()
    endif()
    if(GAMMA_UNITY)
      set_target_properties(${obj} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${GAMMA_UNITY})
    endif()
    target_sources(${target} PRIVATE $<TARGET_OBJECTS:${obj}>)
  endforeach()
endfunction()
