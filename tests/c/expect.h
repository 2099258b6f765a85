/*
 * What the C conformance drivers share (fmi_conformance.c for FMI 2.0, fmi3_conformance.c for FMI 3.0):
 * the last message the FMU logged, expectations that count failures and say where, and the runner of
 * named cases ("list" prints the names). A driver defines EXPECTED_ERROR (its standard's error status,
 * 3 in both) and ERROR_NAME before including this header.
 */
#ifndef EXPECT_H
#define EXPECT_H

#include <stdio.h>
#include <string.h>

static int log_count;
static int last_status;
static char last_message[1024], last_category[64];
static int failures;

#define EXPECT(cond, ...)                      \
    do {                                       \
        if (!(cond)) {                         \
            printf("    line %d: ", __LINE__); \
            printf(__VA_ARGS__);               \
            printf("\n");                      \
            failures++;                        \
        }                                      \
    } while (0)

#define EXPECT_STATUS(call, expected)                                                               \
    do {                                                                                            \
        int s_ = (int)(call);                                                                       \
        EXPECT(s_ == (int)(expected), "%s returned %d, expected %d (last message: %s)", #call, s_, \
               (int)(expected), last_message);                                                      \
    } while (0)

/* A rejected call: the error status, and an error message reached the logger. */
#define EXPECT_REJECTED(call)                                                                               \
    do {                                                                                                    \
        int before_ = log_count;                                                                            \
        int s_ = (int)(call);                                                                               \
        EXPECT(s_ == (int)EXPECTED_ERROR, "%s returned %d, expected " ERROR_NAME, #call, s_);               \
        EXPECT(log_count > before_ && last_status == (int)EXPECTED_ERROR, "%s logged no error message", #call); \
    } while (0)

#define EXPECT_MESSAGE_CONTAINS(text) \
    EXPECT(strstr(last_message, text) != NULL, "last message \"%s\" does not mention \"%s\"", last_message, text)

typedef struct {
    const char *name;
    void (*run)(void);
} Case;

/* Run the cases named in argv[first..argc) (all if none), or list them; the process's exit code. */
static int run_cases(const Case *cases, size_t n_cases, int argc, char **argv, int first) {
    int passed = 0, failed = 0;
    for (size_t i = 0; i < n_cases; i++) {
        int selected = argc == first;
        for (int a = first; a < argc; a++) {
            if (strcmp(argv[a], "list") == 0) {
                printf("%s\n", cases[i].name);
                continue;
            }
            if (strcmp(argv[a], cases[i].name) == 0) selected = 1;
        }
        if (!selected) continue;
        int before = failures;
        cases[i].run();
        printf("%s %s\n", failures == before ? "PASS" : "FAIL", cases[i].name);
        if (failures == before) passed++;
        else failed++;
    }
    if (passed + failed == 0) return argc > first && strcmp(argv[first], "list") == 0 ? 0 : 2;
    printf("%d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}

#endif
