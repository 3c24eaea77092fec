// phi_c schedule optimisation with NLopt (issue: optimizer). Placeholder until implemented.
#pragma once
