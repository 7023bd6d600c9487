# Finds Debian's double-precision Bullet build (libbullet-dev ships *-float64
# libraries next to the single-precision ones). Only BulletCollision and
# LinearMath are used: sagmill needs Bullet's BVH, nothing else.
# Defines BulletDouble::BulletCollision.
find_path(BulletDouble_INCLUDE_DIR btBulletCollisionCommon.h PATH_SUFFIXES bullet)
find_library(BulletDouble_COLLISION_LIBRARY NAMES BulletCollision-float64)
find_library(BulletDouble_LINEARMATH_LIBRARY NAMES LinearMath-float64)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(BulletDouble
  REQUIRED_VARS BulletDouble_INCLUDE_DIR BulletDouble_COLLISION_LIBRARY BulletDouble_LINEARMATH_LIBRARY)
if(BulletDouble_FOUND AND NOT TARGET BulletDouble::BulletCollision)
  add_library(BulletDouble::BulletCollision INTERFACE IMPORTED)
  set_target_properties(BulletDouble::BulletCollision PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${BulletDouble_INCLUDE_DIR}"
    INTERFACE_COMPILE_DEFINITIONS "BT_USE_DOUBLE_PRECISION"
    INTERFACE_LINK_LIBRARIES "${BulletDouble_COLLISION_LIBRARY};${BulletDouble_LINEARMATH_LIBRARY}")
endif()
mark_as_advanced(BulletDouble_INCLUDE_DIR BulletDouble_COLLISION_LIBRARY BulletDouble_LINEARMATH_LIBRARY)
