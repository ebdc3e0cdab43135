// An LD_PRELOAD library that injects faults into glint's file and GL calls, for tests/tools/fault_injection_test.sh
// (docs/robustness.md, "Bad and hostile files"): what a test cannot arrange on a machine where it may not mount a small
// or read-only filesystem, or make a file change between two reads, or make Mesa lose a context. Each fault is chosen
// by an environment variable naming a substring of the paths it applies to:
//
//   GLINT_FAULT_DISK_FULL=S   a file whose path contains S, opened for writing (not the O_EXCL creation of an
//                             atomic output's temporary, which stays real), writes to /dev/full: every write
//                             fails with ENOSPC, whether through write(2), stdio or an ofstream.
//   GLINT_FAULT_READ_ONLY=S   creating a file whose path contains S fails with EROFS.
//   GLINT_FAULT_VANISH=S      the second time a file whose path contains S is opened for reading, it is removed
//                             first (it vanished between two reads; glint reads a texture once, so this must
//                             change nothing).
//   GLINT_FAULT_TRUNCATE=S    the same, but the file is cut to half its size first.
//   GLINT_FAULT_NO_LIBRARY=S  dlopen of a library whose name contains S fails, as if it were not installed.
//   GLINT_FAULT_CONTEXT_LOST=always|once  once a draw call has been issued, glGetError reports GL_CONTEXT_LOST
//                             and glGetGraphicsResetStatus an unknown reset, as after a GPU reset (through the
//                             pointers eglGetProcAddress hands out, which is how glint reaches GL). "once": a
//                             context created after the loss was reported works.
//
// glibc's stdio and libstdc++'s file streams open files through fopen/open, which this library interposes; their
// writes use glibc's internal write, which it cannot, hence /dev/full rather than a failing write().
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define GL_NO_ERROR 0
#define GL_CONTEXT_LOST 0x0507
#define GL_UNKNOWN_CONTEXT_RESET 0x8255

static const char* fault(const char* name) {
  const char* value = getenv(name);
  return value && *value ? value : NULL;
}

static int matches(const char* variable, const char* path) {
  const char* pattern = fault(variable);
  return pattern && path && strstr(path, pattern) != NULL;
}

// The path a call names, as a test names it: glint creates its temporaries with openat in a held output folder and
// writes them through "/proc/self/fd/N" (renderer/base/atomic_file.h), so a descriptor is put back as the path of
// what it holds. `buffer` holds the result where it differs from `path`.
static const char* full_path(int folder, const char* path, char* buffer, size_t size) {
  static const char descriptors[] = "/proc/self/fd/";
  const char* rest = NULL;
  char link[64];
  if (path && strncmp(path, descriptors, sizeof descriptors - 1) == 0) {
    rest = strchr(path + sizeof descriptors - 1, '/');
    if (!rest) {  // a held file itself: its path is what the link says
      const ssize_t length = readlink(path, buffer, size - 1);
      if (length <= 0) return path;
      buffer[length] = '\0';
      return buffer;
    }
    snprintf(link, sizeof link, "%.*s", (int)(rest - path), path);
  } else if (path && folder != AT_FDCWD && path[0] != '/') {
    snprintf(link, sizeof link, "%s%d", descriptors, folder);
    rest = path - 1;  // the name, after a '/' put back below
  } else {
    return path;
  }
  const ssize_t length = readlink(link, buffer, size - 1);
  if (length <= 0) return path;
  buffer[length] = '\0';
  snprintf(buffer + length, size - (size_t)length, "/%s", rest + 1);
  return buffer;
}

static int reads_only(int flags) {
  return (flags & O_ACCMODE) == O_RDONLY;
}

static int reads_only_mode(const char* mode) {
  return mode[0] == 'r' && strchr(mode, '+') == NULL;
}

// The read-opens of matching files so far: a second one would read another file than the first. Textures may be
// opened on worker threads; a test names one texture, so one count serves.
static _Atomic int read_opens = 0;

static void before_read_open(const char* path) {
  if (!matches("GLINT_FAULT_VANISH", path) && !matches("GLINT_FAULT_TRUNCATE", path)) return;
  if (++read_opens != 2) return;
  if (matches("GLINT_FAULT_VANISH", path)) {
    unlink(path);
  } else {
    struct stat status;
    if (stat(path, &status) == 0) truncate(path, status.st_size / 2);
  }
}

typedef int (*openat_function)(int, const char*, int, ...);
typedef FILE* (*fopen_function)(const char*, const char*);

// -1 with errno set where a fault applies, -2 where the real call should go ahead (with `path` replaced by
// *redirect when it is set).
static int injected_open(int folder, const char* named, int flags, const char** redirect) {
  *redirect = NULL;
  char buffer[4096];
  const char* path = full_path(folder, named, buffer, sizeof buffer);
  if (reads_only(flags)) {
    before_read_open(path);
    return -2;
  }
  if ((flags & O_CREAT) && matches("GLINT_FAULT_READ_ONLY", path)) {
    errno = EROFS;
    return -1;
  }
  if (!(flags & O_EXCL) && matches("GLINT_FAULT_DISK_FULL", path)) *redirect = "/dev/full";
  return -2;
}

// The mode argument, which open and openat take only when they may create the file.
#define MODE_ARGUMENT(flags, mode)             \
  do {                                         \
    (mode) = 0;                                \
    if ((flags) & (O_CREAT | O_TMPFILE)) {     \
      va_list arguments;                       \
      va_start(arguments, flags);              \
      (mode) = (mode_t)va_arg(arguments, int); \
      va_end(arguments);                       \
    }                                          \
  } while (0)

// open(path, ...) is openat(AT_FDCWD, path, ...): both go through the real openat (or openat64) here.
static int open_with_faults(openat_function real, int folder, const char* path, int flags, mode_t mode) {
  const char* redirect;
  if (injected_open(folder, path, flags, &redirect) == -1) return -1;
  if (redirect) return real(AT_FDCWD, redirect, O_WRONLY | (flags & O_CLOEXEC));
  return real(folder, path, flags, mode);
}

#define DEFINE_OPEN(name, real_name)                                 \
  int name(const char* path, int flags, ...) {                       \
    static openat_function real = NULL;                              \
    if (!real) real = (openat_function)dlsym(RTLD_NEXT, #real_name); \
    mode_t mode;                                                     \
    MODE_ARGUMENT(flags, mode);                                      \
    return open_with_faults(real, AT_FDCWD, path, flags, mode);      \
  }
#define DEFINE_OPENAT(name)                                     \
  int name(int folder, const char* path, int flags, ...) {      \
    static openat_function real = NULL;                         \
    if (!real) real = (openat_function)dlsym(RTLD_NEXT, #name); \
    mode_t mode;                                                \
    MODE_ARGUMENT(flags, mode);                                 \
    return open_with_faults(real, folder, path, flags, mode);   \
  }
DEFINE_OPEN(open, openat)
DEFINE_OPEN(open64, openat64)
DEFINE_OPENAT(openat)
DEFINE_OPENAT(openat64)

#define DEFINE_FOPEN(name)                                                     \
  FILE* name(const char* named, const char* mode) {                            \
    static fopen_function real = NULL;                                         \
    if (!real) real = (fopen_function)dlsym(RTLD_NEXT, #name);                 \
    char buffer[4096];                                                         \
    const char* path = full_path(AT_FDCWD, named, buffer, sizeof buffer);      \
    if (reads_only_mode(mode)) {                                               \
      before_read_open(path);                                                  \
      return real(named, mode);                                                \
    }                                                                          \
    if (matches("GLINT_FAULT_READ_ONLY", path)) {                              \
      errno = EROFS;                                                           \
      return NULL;                                                             \
    }                                                                          \
    if (matches("GLINT_FAULT_DISK_FULL", path)) return real("/dev/full", "w"); \
    return real(named, mode);                                                  \
  }
DEFINE_FOPEN(fopen)
DEFINE_FOPEN(fopen64)

void* dlopen(const char* file, int flags) {
  static void* (*real)(const char*, int) = NULL;
  if (!real) real = (void* (*)(const char*, int))dlsym(RTLD_NEXT, "dlopen");
  // The real dlopen of a name that does not exist sets dlerror() as a missing library would.
  if (matches("GLINT_FAULT_NO_LIBRARY", file)) return real("libglint-fault-injected-not-installed.so", flags);
  return real(file, flags);
}

// ---------------------------------------------------------------------------------------------------------
// GL context loss

typedef void (*gl_function)(void);
typedef unsigned int (*get_error_function)(void);
typedef void (*draw_elements_function)(unsigned int, int, unsigned int, const void*);
typedef void (*draw_arrays_function)(unsigned int, int, int);

static int drawn = 0;          // a draw call since the context was created
static int loss_reported = 0;  // glGetError has said GL_CONTEXT_LOST
static int recovered = 0;      // "once", and a new context was created after the loss
static get_error_function real_get_error = NULL;
static draw_elements_function real_draw_elements = NULL;
static draw_arrays_function real_draw_arrays = NULL;
typedef void (*draw_elements_instanced_function)(unsigned int, int, unsigned int, const void*, int);
typedef void (*draw_arrays_instanced_function)(unsigned int, int, int, int);
static draw_elements_instanced_function real_draw_elements_instanced = NULL;
static draw_arrays_instanced_function real_draw_arrays_instanced = NULL;

static unsigned int lost_get_error(void) {
  if (drawn && !recovered) {
    loss_reported = 1;
    return GL_CONTEXT_LOST;
  }
  return real_get_error ? real_get_error() : GL_NO_ERROR;
}
static unsigned int lost_reset_status(void) {
  return drawn && !recovered ? GL_UNKNOWN_CONTEXT_RESET : GL_NO_ERROR;
}

void* eglCreateContext(void* display, void* config, void* share, const int* attributes) {
  static void* (*real)(void*, void*, void*, const int*) = NULL;
  if (!real) real = (void* (*)(void*, void*, void*, const int*))dlsym(RTLD_NEXT, "eglCreateContext");
  const char* mode = fault("GLINT_FAULT_CONTEXT_LOST");
  if (mode && strcmp(mode, "once") == 0 && loss_reported) recovered = 1;
  drawn = 0;
  return real(display, config, share, attributes);
}
static void counted_draw_elements(unsigned int mode, int count, unsigned int type, const void* indices) {
  real_draw_elements(mode, count, type, indices);
  drawn = 1;
}
static void counted_draw_arrays(unsigned int mode, int first, int count) {
  real_draw_arrays(mode, first, count);
  drawn = 1;
}

static void counted_draw_elements_instanced(unsigned int mode, int count, unsigned int type, const void* indices,
                                            int instances) {
  real_draw_elements_instanced(mode, count, type, indices, instances);
  drawn = 1;
}
static void counted_draw_arrays_instanced(unsigned int mode, int first, int count, int instances) {
  real_draw_arrays_instanced(mode, first, count, instances);
  drawn = 1;
}

gl_function eglGetProcAddress(const char* name) {
  static gl_function (*real)(const char*) = NULL;
  if (!real) real = (gl_function(*)(const char*))dlsym(RTLD_NEXT, "eglGetProcAddress");
  gl_function function = real(name);
  if (!fault("GLINT_FAULT_CONTEXT_LOST") || !function) return function;
  if (strcmp(name, "glGetError") == 0) {
    real_get_error = (get_error_function)function;
    return (gl_function)lost_get_error;
  }
  if (strncmp(name, "glGetGraphicsResetStatus", 24) == 0) return (gl_function)lost_reset_status;
  if (strcmp(name, "glDrawElements") == 0) {
    real_draw_elements = (draw_elements_function)function;
    return (gl_function)counted_draw_elements;
  }
  if (strcmp(name, "glDrawArrays") == 0) {
    real_draw_arrays = (draw_arrays_function)function;
    return (gl_function)counted_draw_arrays;
  }
  if (strcmp(name, "glDrawElementsInstanced") == 0) {
    real_draw_elements_instanced = (draw_elements_instanced_function)function;
    return (gl_function)counted_draw_elements_instanced;
  }
  if (strcmp(name, "glDrawArraysInstanced") == 0) {
    real_draw_arrays_instanced = (draw_arrays_instanced_function)function;
    return (gl_function)counted_draw_arrays_instanced;
  }
  return function;
}
