; SPDX-License-Identifier: GPL-3.0-or-later
; The AMLFC package's loader (GPL-3.0-or-later, ../COPYING): VESC Tool packs this file with the
; package binary; at start the firmware runs it, which places the binary and calls its init.
(import "../build/vesc/amlfc_vesc.bin" 'amlfc)
(load-native-lib amlfc)

; Settings: the scenario files' keys, units and ranges (README.md lists every one), e.g.
; (amlfc-set 'pushback_duty 0.8)
; (amlfc-get 'pushback_duty)
; AMLFC's robust adaptive law and its options (README.md lists their ranges), e.g.
; (amlfc-set 'law 'robust)
; (amlfc-set 'sigma_per_s 0.2)
; (amlfc-set 'rate_period_s 0.005)
