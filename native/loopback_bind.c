/* LD_PRELOAD shim: a bind() to every interface (0.0.0.0 or ::) becomes a bind() to loopback.
 *
 * roscpp nodes (robot_state_publisher here) bind their XML-RPC server to every interface whatever ROS_IP
 * says; loaded into them by the launch files when ROS_IP is a loopback address (the Makefile and the tests
 * set UR10_CATCH_LOOPBACK_PRELOAD), it keeps the whole system on 127.0.0.1. See docs/network.md, "Loopback by default".
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <netinet/in.h>
#include <string.h>
#include <sys/socket.h>

typedef int (*bind_fn)(int, const struct sockaddr *, socklen_t);

int bind(int fd, const struct sockaddr *addr, socklen_t len) {
  static bind_fn real_bind = NULL;
  if (real_bind == NULL) real_bind = (bind_fn)dlsym(RTLD_NEXT, "bind");
  if (addr != NULL && addr->sa_family == AF_INET && len >= sizeof(struct sockaddr_in)) {
    struct sockaddr_in local;
    memcpy(&local, addr, sizeof local);
    if (local.sin_addr.s_addr == htonl(INADDR_ANY)) {
      local.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      return real_bind(fd, (const struct sockaddr *)&local, sizeof local);
    }
  } else if (addr != NULL && addr->sa_family == AF_INET6 && len >= sizeof(struct sockaddr_in6)) {
    struct sockaddr_in6 local;
    memcpy(&local, addr, sizeof local);
    if (memcmp(&local.sin6_addr, &in6addr_any, sizeof local.sin6_addr) == 0) {
      local.sin6_addr = in6addr_loopback;
      return real_bind(fd, (const struct sockaddr *)&local, sizeof local);
    }
  }
  return real_bind(fd, addr, len);
}
