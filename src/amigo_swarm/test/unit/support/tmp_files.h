/* Test helper (amigo_swarm unit tests): a per-process scratch directory and files written into it, for
 * the tests that load scenario / shape / gains files (test_mission, test_scenario). */
#ifndef AMIGO_SWARM_TEST_TMP_FILES_H
#define AMIGO_SWARM_TEST_TMP_FILES_H

#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

/* dir := /tmp/amigo_test_<tag>_<pid>, created */
static inline void tmp_dir_make(char *dir, size_t n, const char *tag)
{
    snprintf(dir, n, "/tmp/amigo_test_%s_%ld", tag, (long)getpid());
    char cmd[300];
    snprintf(cmd, sizeof cmd, "mkdir -p %s", dir);
    ck_assert_int_eq(system(cmd), 0);
}

/* removes dir and what is in it (best effort) */
static inline void tmp_dir_remove(const char *dir)
{
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    if (system(cmd) != 0) { /* best effort */ }
}

/* writes dir/name with text; returns the path (static buffer: valid until the next call) */
static inline const char *tmp_write_file(const char *dir, const char *name, const char *text)
{
    static char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    ck_assert_ptr_nonnull(f);
    fputs(text, f);
    fclose(f);
    return path;
}

#endif
