# IceTConfigureValues.cmake - the numbers baked into IceTConfig.h.
#
# ICET_MAGIC_K and ICET_MAX_IMAGE_SPLIT take their first default from the
# environment at configure time (as upstream), so a batch system can pick
# them without editing the cache.  ICET_LAYER_COUNT_T names the integer type
# of per-pixel fragment counts in layered images.

# Default of a positive integer cache value, from the environment if it
# holds an integer of at least `min`.
function(icet_env_default var fallback min)
  set(value ${fallback})
  if(DEFINED ENV{${var}})
    set(env "$ENV{${var}}")
    if(env MATCHES "^[0-9]+$" AND NOT env LESS min)
      set(value ${env})
    else()
      message(WARNING "Ignoring environment ${var}=\"${env}\" (needs an integer >= ${min}).")
    endif()
  endif()
  set(${var}_DEFAULT ${value} PARENT_SCOPE)
endfunction()

if(CMAKE_SYSTEM_NAME MATCHES "^BlueGene")
  set(icet_magic_k_fallback 16)
else()
  set(icet_magic_k_fallback 8)
endif()
icet_env_default(ICET_MAGIC_K ${icet_magic_k_fallback} 2)
set(ICET_MAGIC_K ${ICET_MAGIC_K_DEFAULT} CACHE STRING
  "Preferred group size of the radix-k and radix-kr strategies (> 1)")
if(NOT ICET_MAGIC_K MATCHES "^[0-9]+$" OR ICET_MAGIC_K LESS 2)
  message(SEND_ERROR "ICET_MAGIC_K must be an integer greater than 1 (is \"${ICET_MAGIC_K}\").")
endif()

icet_env_default(ICET_MAX_IMAGE_SPLIT 500000 1)
set(ICET_MAX_IMAGE_SPLIT ${ICET_MAX_IMAGE_SPLIT_DEFAULT} CACHE STRING
  "Upper bound on the number of partitions an image is split into (> 0)")
if(NOT ICET_MAX_IMAGE_SPLIT MATCHES "^[0-9]+$" OR ICET_MAX_IMAGE_SPLIT LESS 1)
  message(SEND_ERROR "ICET_MAX_IMAGE_SPLIT must be an integer greater than 0 (is \"${ICET_MAX_IMAGE_SPLIT}\").")
endif()

# Only IceTConfig.h's own types are usable there (IceTUByte etc. come later,
# in IceT.h).
set(ICET_LAYER_COUNT_TYPES
  IceTUnsignedInt8 IceTUnsignedInt16 IceTUnsignedInt32 IceTUnsignedInt64)
set(ICET_LAYER_COUNT_T IceTUnsignedInt8 CACHE STRING
  "Integer type of per-pixel fragment counts in layered images; widen it if a pixel can collect more than 255 fragments over all ranks")
set_property(CACHE ICET_LAYER_COUNT_T PROPERTY STRINGS ${ICET_LAYER_COUNT_TYPES})
if(NOT ICET_LAYER_COUNT_T IN_LIST ICET_LAYER_COUNT_TYPES)
  message(SEND_ERROR "ICET_LAYER_COUNT_T must be one of ${ICET_LAYER_COUNT_TYPES} (is \"${ICET_LAYER_COUNT_T}\").")
endif()
# The most fragments a pixel may hold: the type's range, capped by IceTInt
# (num_layers is an IceTInt).
if(ICET_LAYER_COUNT_T STREQUAL "IceTUnsignedInt8")
  set(ICET_LAYER_COUNT_MAX 255)
elseif(ICET_LAYER_COUNT_T STREQUAL "IceTUnsignedInt16")
  set(ICET_LAYER_COUNT_MAX 65535)
else()
  set(ICET_LAYER_COUNT_MAX 2147483647)
endif()
