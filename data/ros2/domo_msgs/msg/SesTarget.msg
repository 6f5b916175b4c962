# One target on the Sensory EgoSphere (thesis §6.3): [theta, phi, r] in the frame {S}.
uint32 id
string label
float64 theta
float64 phi
float64 r
float64 weight
