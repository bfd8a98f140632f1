"""The forms that only look like a speech act (NEITHER): the clinician's own plan, questions proper,
requests for details, commands to devices, checks of understanding, talk about third parties,
reported advice. One regular expression per form, over text already normalised by
rules.normalise. Pure: no I/O."""
from __future__ import annotations

import re

from services.gsd.rule_words import ACT

HOW_CAN = re.compile(r"\bhow (far|long|much|many|often|well|easily|quickly)( \w+){0,4} (can|could|do|would|did) you\b")
PLAN = re.compile(r"\b(i'm|i am|i'll|i will|we're|we are|we'll|we will|i'm just|i'm gonna|i'd like to|let me|"
                   r"let's|i want to|i need to|i'm now going to|i'm going to now)( just| now| quickly| also)*"
                   r"( going to| gonna)?( just| now| quickly| also)* (listen|examine|check|have|take|feel|look|"
                   r"do|refer|send|prescribe|order|arrange|write|book|start|test|press|measure|ask|see|give|"
                   r"put|pop|shine|tap|run|get a|get some|get the|organise|organize|pass)\b")
AUX_Q = re.compile(r"^(?:(?:ok(?:ay)?|and|so|right|now|alright)[,]?\s+)*(does|do(?! (the|a|some|this|that|it|your|ten|"
                    r"both|these|those|them|five|three|exactly)\b)|did|has|have(?! (a|an|some|sips|another|nothing|plenty|"
                    r"one|two|more|someone)\b)|had|is|are|was|"
                    r"were|any|how(?! about if you)|what|when|where|why|which|who|whereabouts|anything)\b")
WHEN_YOU = re.compile(r"\b(when|if|whenever|after|while) you (\w+ )?" + ACT)
# "date on birth": what ASR made of "date of birth" in the demo
INFO = re.compile(r"(?<!with your )(?<!with your name and )\b(name|date (of|on|a|and) birth|birth ?date|address|(phone|contact|mobile|telephone) number|postcode|"
                  r"next of kin|your email|email address|contact details|nhs number|occupation|your age|how old)\b")
DEVICE = re.compile(r"^(?:(?:ok(?:ay)?|um|uh|so|and|hey)[,]?\s+)*(?:(computer|alexa|siri|dax|dragon|system|google|dictation|note,? patient|patient (has )?(consented|agreed|declined)|"
                     r"assistant|printer)\b|(pull up|bring up|open up|open) (the|his|her|their) (?!(sore|"
                     r"painful|bit|area|spot|place|part|rash|wound|lump|other|good|bad|left|right|mouth|eyes?|hands?|fists?) )|"
                     r"show me (the|his|her|their) ([\w-]+ )?(last|latest|previous|recent|most recent|chart|notes?|results?|scans?|"
                     r"x-rays?|xrays?|labs?|images?|file|records?|letter|reports?|ecg|mri|ct|bloods?|films?|imaging)\b)")
UNDERSTAND = re.compile(r"(does (that|this|it|everything) (all )?make sense|do you understand|is (that|this) clear|"
                         r"any questions(?!,? or (does|would) (that|this) sound)|(?<!how )does that sound(?! (like )?(ok|okay|alright|all right|fine|good|(a|an) (good|ok|okay|reasonable|fair|decent) plan)\b)|have you got that|you with me|are you following|"
                         r"do you follow|that make sense)")
#: "call us if you have any questions": the questions are when to get in touch, not a check of understanding
CONTACT_QUESTIONS = re.compile(r"\b(call|ring|phone|contact|get in touch( with)?|give (us|me) a (call|ring|bell))( us| me| the (surgery|clinic|office))?"
                               r"( back)? if you (have|think of|'ve got|'ve) any (other |more |further )?questions|"
                               r"\bif you (have|think of|'ve got|'ve) any (other |more |further )?questions( or concerns)?,? (just |please |do )?"
                               r"(call|ring|phone|contact|get in touch|give (us|me) a (call|ring|bell))\b")
THIRD = re.compile(r"^(?:(?:ok(?:ay)?|so|and|right)[,]?\s+)*(nurse|sister|doctor|dr|"
                    r"your (mum|mom|dad|wife|husband|partner)|can someone|could someone)\b|"
                   r"\b(can|could|would) you (please |just )?(ask|tell) (him|her|them|mum|dad|the patient)( if| whether| how| what| when| where| about)\b|"
                   r"\b(can|could) you (please |just )?(grab|fetch) me\b|\b(can|could) you (please |just )?draw up\b|"
                   r"\b(can|could) you (please |just )?pull up (his|her|their|the)\b")
# a first-person plan of any action, for "<plan>, is that alright?"
FP_PLAN = re.compile(r"\b(i'd like to|i would like to|i'm going to|i'm gonna|i'll|i will|we'd like to|we'll|we will|"
                      r"we're going to|i want to|i need to|let me(?! know\b)|i'd just like to|the plan is|we could|i could|i can|"
                      r"we can|i'd like us to|can i|could i|may i|before (i|we)|(he|she|they|we)('ll| will|'d| would)? (need|needs|usually|"
                      r"normally|have to|has to|should)|we('d| would) (usually|normally|also|just))\b")
# someone else's direction reported, or what people usually do: "they said to take two", "most people take it at night"
REPORTED = re.compile(r"\b((they|he|she|the leaflet|the label|the packet|the box|the doctor|the nurse|the pharmacist|"
                       r"the physio|the consultant|your gp|the gp|most people|some people|a lot of people|people|someone)"
                       r"( \w+)? (said|says|told|tell|usually|often|normally|prefer|take|use|find|put|recommended)|"
                       r"(she|he|they) (was|were) (instructed|told|advised|asked) to|"
                       r"(did|have|has) (they|he|she|anyone|someone|the \w+) (tell|told|ask|asked|say|said|advise|advised|"
                       r"recommend|recommended))\b")
DEVICE2 = re.compile(r"^(?:(?:ok(?:ay)?|um|uh|so|and|hey|please)[,]?\s+)*((stop|start|pause|end|resume|finali[sz]e|save|sign|"
                      r"begin|open|close)( the| a| a new| this)? (dictation|recording|note|encounter|scribe|transcription|"
                      r"template|order|prescription|visit)|(add|change|insert|delete|update|amend|remove)( \w+){0,3} "
                      r"(plan|diagnosis|template|note|problem list|medication list|allerg\w+|record|chief complaint|history|hpi|"
                      r"assessment|exam|impression)|note to self|(insert|paste|use) (the )?(smart ?|dot ?)?(phrase|template)|"
                      r"(insert|paste) (the|a|his|her|their) ([\w-]+ ){0,2}(paragraph|section|text|instructions)|.*\bcopy and paste\b|"
                      r"(put|mark|enter|record|document|chart|code) (that|it|this) (in |down )?as|correct (that|it) to|"
                      r"use ((my|the|our) )?([\w-]+ ){0,4}template|use (the |my )?(last|previous) (visit|note|exam)|(please |also )*(note|add) (that|the following)|.*\bthe following changes|"
                      r"(just )?put (down )?that (he|she|they|the patient|patient)|use (the )?review of (systems|symptoms)|(please )?(put|add|document|note)( that| this| it)? (under|in) (the )?"
                      r"(interval history|history|hpi|assessment|plan|ros|review of systems|physical exam|impression|note))\b")
# "can you walk without pain?", "could you get out of bed this morning?": an ability, not a direction
ABILITY = re.compile(r"\b(what|which|how|where|when)( \w+){0,2} (would|could|can|"
                      r"will) you\b|"
                      r"^(?:(?:ok(?:ay)?|and|so|right|now|alright|um)[,]?\s+)*(can|could|are) you(?! show me\b)( still| even| actually)?"
                      r"( able to)? \w+\b.*\b(without(?! (moving|bending|lifting|letting|turning|holding)\b)|at home|at all|on your own|by yourself|in time|anymore|any more|"
                      r"properly|normally|this morning|first thing|yesterday|after the|since|these days|recently|when (you're|you are|it's|it is|it gets)"
                      r" \w+|or (do|does|is|are|did) (you|it|they|that|this))\b|\b(can|could) you \w+ (your|the|it|them|that)( \w+)? (okay|ok|alright|all right|fine|"
                      r"normally|properly)\W*$|"
                      r"\b(would you be|are you|were you) able to\b(?!.*\bfor me\b)|"
                      r"\b(can|could) you (just )?(tell me (in your own words )?(how|what|when) you('re| are|'ll| will) (going to |gonna )?(take|use|do)|remember|recall|spell|let me know|give me (a|an|your) (contact|number|idea|"
                      r"rough|sense|score)|say (a bit|roughly|more|how|what|when)|keep (fluids|food|anything|it) down|go over|"
                      r"try to remember|run (me )?through|repeat (that|it)|say (that|it) again|read me (what|the))\b|\bwould you say\b|^(?:(?:and|so|okay|ok)[,]?\s+)*do (the|your) \w+ (make|go|feel|"
                      r"get|hurt|cause|seem|look|work|help|stop|keep|ache|swell|tingle|burn|itch|change|turn)\b")
