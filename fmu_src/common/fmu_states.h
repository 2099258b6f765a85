/*
 * FMU states handed out to a host, whatever the FMI version: each instance keeps a list of the
 * states it gave out, so that a state passed back is checked to be one of them; a state holds the
 * layer's mode and the model's bytes, and serializes behind a header naming its layer and model.
 */
#ifndef FMU_STATES_H
#define FMU_STATES_H

#include <stddef.h>
#include <stdint.h>

#include "fmu_model.h"

typedef struct FmuState {
    uint64_t magic;        /* the layer's, while the state lives; cleared when it is freed */
    struct FmuState *next; /* the instance's list of live states */
    uint64_t mode;         /* the layer's instance state when it was saved */
    unsigned char model[]; /* model_state_size() bytes */
} FmuState;

/* 1 if state is one of the list's. */
int fmu_state_live(FmuState *const *list, const void *state);

/* Save the model and mode into `into` (a live state, overwritten) or, if NULL, a new state put on the
 * list; returns the state, or NULL when out of memory. */
FmuState *fmu_state_save(FmuState **list, FmuState *into, uint64_t magic, uint64_t mode, const Model *model);

/* Take a live state off the list and free it; 0 if it is not one of the list's. */
int fmu_state_free(FmuState **list, void *state);
void fmu_states_free_all(FmuState **list);

/* The bytes of a serialized state: a header (the layer's magic, the model's GUID or instantiation
 * token, the sizes, the mode) and the model's bytes. */
size_t fmu_state_serialized_size(void);
void fmu_state_serialize(const FmuState *state, uint64_t magic, unsigned char *bytes);

/* Why `bytes` (fmu_state_serialized_size() of them) are not a state this layer and model can take
 * back, NULL if they are: the mode must be a single bit of allowed_modes. *corrupt is set when the
 * header is this FMU's but what follows is not valid. */
const char *fmu_state_check_serialized(const unsigned char *bytes, uint64_t magic, unsigned allowed_modes,
                                       int *corrupt);

/* A new state on the list from checked serialized bytes; NULL when out of memory. */
FmuState *fmu_state_deserialize(FmuState **list, uint64_t magic, const unsigned char *bytes);

#endif
