/* LD_PRELOAD shim, loaded before libfaketime: timed waits that keep to libfaketime's dilated clock.
 *
 * The grader (ur10_catch.grade) runs a submission's whole ROS graph under `faketime -f "+0 xN"`. libfaketime
 * 0.9.10 (Debian 11 to 13) scales sleeps, poll and select, but its timed waits on semaphores and condition
 * variables do not keep to its clock (libfaketime issues #390 and #469, measured here on Debian 12):
 *   - sem_clockwait and pthread_cond_clockwait are not intercepted, so a deadline taken from the faked clock is
 *     handed to the kernel as it is, and Python 3.11's `threading.Event().wait(1.0)` under x10 never returns;
 *   - its sem_timedwait waits too long: the same wait on Python 3.8 took 19.5 s of wall time instead of 0.1 s.
 * Python's locks, rospy's and tf's waits and C++'s std::condition_variable are all built on these, so each wait
 * here is turned into what it means on the faked clock: the time left to its deadline there, divided by the
 * rate, waited for on the real monotonic clock by glibc's own function.
 *
 * The rate is read from FAKETIME (the `xN` of "+0 xN", as the faketime command sets it); 1 without one.
 */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <pthread.h>
#include <semaphore.h>
#include <stdlib.h>
#include <string.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#define LONGEST_WAIT_S 1e9   /* a deadline further than this (s of real time) is waited for this long */

typedef int (*sem_clockwait_fn)(sem_t *, clockid_t, const struct timespec *);
typedef int (*cond_clockwait_fn)(pthread_cond_t *, pthread_mutex_t *, clockid_t, const struct timespec *);

/* The clock's rate: N in FAKETIME's "xN", 1 when there is none. */
static double rate(void) {
  static double cached = 0.0;
  if (cached > 0.0) return cached;
  const char *spec = getenv("FAKETIME");
  const char *x = spec ? strrchr(spec, 'x') : NULL;
  double r = x ? strtod(x + 1, NULL) : 1.0;
  cached = r > 0.0 ? r : 1.0;
  return cached;
}

static double seconds(const struct timespec *t) { return (double)t->tv_sec + t->tv_nsec * 1e-9; }

/* The real CLOCK_MONOTONIC deadline of a wait until `deadline` on the faked clock `clock`. */
static struct timespec real_deadline(clockid_t clock, const struct timespec *deadline) {
  struct timespec faked_now, real_now, out;
  clock_gettime(clock, &faked_now);                       /* libfaketime's: the clock the caller read */
  syscall(SYS_clock_gettime, CLOCK_MONOTONIC, &real_now);  /* the kernel's */
  double left_s = (seconds(deadline) - seconds(&faked_now)) / rate();
  if (left_s < 0.0) left_s = 0.0;
  if (left_s > LONGEST_WAIT_S) left_s = LONGEST_WAIT_S;
  double end_s = seconds(&real_now) + left_s;
  out.tv_sec = (time_t)end_s;
  out.tv_nsec = (long)((end_s - (double)out.tv_sec) * 1e9);
  if (out.tv_nsec >= 1000000000L) { out.tv_sec += 1; out.tv_nsec -= 1000000000L; }
  if (out.tv_nsec < 0) out.tv_nsec = 0;
  return out;
}

static sem_clockwait_fn glibc_sem_clockwait(void) {
  static sem_clockwait_fn fn = NULL;
  if (fn == NULL) fn = (sem_clockwait_fn)dlsym(RTLD_NEXT, "sem_clockwait");
  return fn;
}

static cond_clockwait_fn glibc_cond_clockwait(void) {
  static cond_clockwait_fn fn = NULL;
  if (fn == NULL) fn = (cond_clockwait_fn)dlsym(RTLD_NEXT, "pthread_cond_clockwait");
  return fn;
}

int sem_clockwait(sem_t *sem, clockid_t clock, const struct timespec *deadline) {
  struct timespec end = real_deadline(clock, deadline);
  return glibc_sem_clockwait()(sem, CLOCK_MONOTONIC, &end);
}

int sem_timedwait(sem_t *sem, const struct timespec *deadline) {
  struct timespec end = real_deadline(CLOCK_REALTIME, deadline);
  return glibc_sem_clockwait()(sem, CLOCK_MONOTONIC, &end);
}

int pthread_cond_clockwait(pthread_cond_t *cond, pthread_mutex_t *mutex, clockid_t clock,
                           const struct timespec *deadline) {
  struct timespec end = real_deadline(clock, deadline);
  return glibc_cond_clockwait()(cond, mutex, CLOCK_MONOTONIC, &end);
}
