// The contact laws shared by pair gran/jkr/bond and fix wall/servo, so that a particle pressed
// against a wall and against another particle follow the same physics: one header per law
// family in gran_laws/, each with its coefficients, their checks, its mixing rule for two types,
// its number of history values and an inline kernel. A wall is the limit of a sphere of infinite
// radius and mass (gran_laws/common.h).
//   gran_laws/normal.h      jkr, hertz/material (and the Hertz force of a wall contact)
//   gran_laws/damping.h     velocity, mass_velocity, viscoelastic, tsuji
//   gran_laws/tangential.h  mindlin
//   gran_laws/rolling.h     sds
//   gran_laws/twisting.h    marshall
//   gran_laws/spring.h      the history spring with its Coulomb limit of the last three
#ifndef CFDDEM_GRAN_CONTACT_LAWS_H
#define CFDDEM_GRAN_CONTACT_LAWS_H

#include "gran_laws/common.h"
#include "gran_laws/damping.h"
#include "gran_laws/normal.h"
#include "gran_laws/rolling.h"
#include "gran_laws/spring.h"
#include "gran_laws/tangential.h"
#include "gran_laws/twisting.h"

#endif
