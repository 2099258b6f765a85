/*
 * The C drivers' only platform dependencies: loading a shared library (dlopen, dlsym, dlclose,
 * dlerror) and threads (pthread_create, pthread_join). On POSIX these are <dlfcn.h> and
 * <pthread.h>; on Windows (MinGW-w64) the same names map onto LoadLibrary, GetProcAddress,
 * FreeLibrary and CreateThread, so that the drivers run unchanged against the FMU's DLL.
 */
#ifndef PORTABLE_DL_H
#define PORTABLE_DL_H

#ifndef _WIN32
#include <dlfcn.h>
#include <pthread.h>
#else
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <windows.h>

#define RTLD_NOW 0   /* LoadLibrary resolves everything at load time */
#define RTLD_LOCAL 0 /* and keeps each DLL's symbols its own */

static inline void *dlopen(const char *path, int flags) {
    (void)flags;
    return (void *)LoadLibraryA(path);
}

static inline void *dlsym(void *library, const char *name) {
    FARPROC address = GetProcAddress((HMODULE)library, name);
    void *pointer;
    memcpy(&pointer, &address, sizeof pointer); /* a function's address as dlsym gives it */
    return pointer;
}

static inline int dlclose(void *library) { return FreeLibrary((HMODULE)library) ? 0 : -1; }

static inline const char *dlerror(void) {
    static char message[64];
    snprintf(message, sizeof message, "LoadLibrary failed with Windows error %lu", (unsigned long)GetLastError());
    return message;
}

typedef HANDLE pthread_t;

typedef struct {
    void *(*start)(void *);
    void *arg;
} PortableThreadStart;

static inline DWORD WINAPI portable_thread_main(LPVOID parameter) {
    PortableThreadStart start = *(PortableThreadStart *)parameter;
    free(parameter);
    start.start(start.arg);
    return 0;
}

/* Only what the drivers use: default attributes (NULL), no return value collected. */
static inline int pthread_create(pthread_t *thread, const void *attributes, void *(*start)(void *), void *arg) {
    PortableThreadStart *parameter = (PortableThreadStart *)malloc(sizeof *parameter);
    if (attributes || !parameter) {
        free(parameter);
        return -1;
    }
    parameter->start = start;
    parameter->arg = arg;
    *thread = CreateThread(NULL, 0, portable_thread_main, parameter, 0, NULL);
    if (!*thread) {
        free(parameter);
        return -1;
    }
    return 0;
}

static inline int pthread_join(pthread_t thread, void **result) {
    if (result) *result = NULL;
    DWORD waited = WaitForSingleObject(thread, INFINITE);
    CloseHandle(thread);
    return waited == WAIT_OBJECT_0 ? 0 : -1;
}
#endif

#endif
