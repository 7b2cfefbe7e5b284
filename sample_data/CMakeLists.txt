# The synthetic demolition scene (library volchange::scene and the volchange-make-scene program).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/scene/CMakeLists.txt)
  add_subdirectory(scene)
endif()
