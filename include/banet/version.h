/* BANet-CL version: the one place it is written (CMakeLists.txt reads it from here). */
#ifndef BANET_VERSION_H
#define BANET_VERSION_H

#define BANET_VERSION_MAJOR 0
#define BANET_VERSION_MINOR 1
#define BANET_VERSION_PATCH 0

#endif /* BANET_VERSION_H */
