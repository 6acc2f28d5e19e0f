# The built-in worlds are TOML files (config/worlds/*.toml) compiled into the library as text
# and read by the same parser as users' files, so there is one description of each, not two.
# A new file there is a new built-in world, named by its file name.
set(world_config_dir ${PROJECT_SOURCE_DIR}/config/worlds)
file(GLOB world_files CONFIGURE_DEPENDS ${world_config_dir}/*.toml)
list(SORT world_files)
# The paper's worlds first, then the others in file-name order.
set(world_order stable changing)
foreach(file ${world_files})
  get_filename_component(world_name ${file} NAME_WE)
  if(NOT world_name IN_LIST world_order)
    list(APPEND world_order ${world_name})
  endif()
endforeach()
set(STAYGO_BUILTIN_WORLDS "")
set(STAYGO_BUILTIN_WORLD_NAMES "")
foreach(world_name ${world_order})
  set(file ${world_config_dir}/${world_name}.toml)
  file(READ ${file} world_text)
  string(APPEND STAYGO_BUILTIN_WORLDS
         "    {\"${world_name}\", \"config/worlds/${world_name}.toml\", R\"staygo_toml(${world_text})staygo_toml\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
endforeach()
configure_file(builtin_worlds.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_worlds.cpp @ONLY)

staygo_module(world SOURCES world.cpp world_toml.cpp trace.cpp
              ${CMAKE_CURRENT_BINARY_DIR}/builtin_worlds.cpp
              DEPS staygo_mission staygo_core LIBS tomlplusplus::tomlplusplus fmt::fmt)
